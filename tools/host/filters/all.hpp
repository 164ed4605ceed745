// The registry entries, one per filter source file (filters/<name>.cpp).
#pragma once

#include "tools/host/filters/filter.hpp"

namespace emu::host::filters {

FilterInfo seed_ekf_info();       // seed_ekf.cpp
FilterInfo gekf_info();           // gekf.cpp
FilterInfo robust_info();         // robust.cpp
FilterInfo gyro_info();           // baselines.cpp
FilterInfo accel_info();          // baselines.cpp
FilterInfo complementary_info();  // complementary.cpp
FilterInfo madgwick_info();       // madgwick.cpp
FilterInfo mahony_info();         // mahony.cpp

}  // namespace emu::host::filters
