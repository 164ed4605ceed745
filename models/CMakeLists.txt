# models/: behaviour that knows nothing of the MCU (DESIGN.md). core/ is the vocabulary,
# chips/ the board's chips.
file(GLOB EMU_MODELS_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp)
add_library(emu_models_core STATIC ${EMU_MODELS_CORE_SOURCES})
target_include_directories(emu_models_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(emu_models_core PUBLIC PkgConfig::SYSTEMC fmt::fmt Eigen3::Eigen)
emu_precompile_headers(emu_models_core systemc fmt/format.h)

file(GLOB EMU_MODELS_CHIPS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/chips/*.cpp)
add_library(emu_models_chips STATIC ${EMU_MODELS_CHIPS_SOURCES} ${PROJECT_SOURCE_DIR}/cmake/empty.cpp)
target_link_libraries(emu_models_chips PUBLIC emu_models_core)
emu_precompile_headers(emu_models_chips systemc Eigen/Geometry fmt/format.h)

# motion/: trajectories and motion primitives (pure maths, no SystemC).
file(GLOB EMU_MODELS_MOTION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/motion/*.cpp)
add_library(emu_models_motion STATIC ${EMU_MODELS_MOTION_SOURCES} ${PROJECT_SOURCE_DIR}/cmake/empty.cpp)
target_include_directories(emu_models_motion PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(emu_models_motion PUBLIC Eigen3::Eigen)
emu_precompile_headers(emu_models_motion Eigen/Geometry)
