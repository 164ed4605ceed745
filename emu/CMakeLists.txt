# emu/: the platform. mcu/ is the PIC24FJ64GB004; sim/ the run loop and trace sinks; board/
# the IMU board's netlist.
file(GLOB EMU_MCU_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mcu/*.cpp)
add_library(emu_mcu STATIC ${EMU_MCU_SOURCES})
target_include_directories(emu_mcu PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/emu/mcu
                                          ${PROJECT_SOURCE_DIR}/firmware/mcu)
target_link_libraries(emu_mcu PUBLIC emu_models_core ${CMAKE_DL_LIBS})
emu_precompile_headers(emu_mcu systemc fmt/format.h)

file(GLOB EMU_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sim/*.cpp
                                            ${CMAKE_CURRENT_SOURCE_DIR}/board/*.cpp)
add_library(emu_sim STATIC ${EMU_SIM_SOURCES})
target_include_directories(emu_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(emu_sim PUBLIC emu_mcu emu_models_chips emu_models_motion emu_host nlohmann_json::nlohmann_json)
emu_precompile_headers(emu_sim systemc Eigen/Geometry nlohmann/json.hpp fmt/format.h)
