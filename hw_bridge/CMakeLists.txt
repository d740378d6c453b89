# Real robots on the bus. The library is pure of DDS and YAML: drivers (Aseba, MAVLink) and
# the real-time bridge loop. node/ binds it to the bus as levyswarm-bridge.
add_library(levyswarm_hw_bridge STATIC
  src/aseba.cc
  src/aseba_failsafe.cc
  src/bridge_loop.cc
  src/mavlink.cc
  src/mavlink_driver.cc
  src/socket.cc
  src/thymio.cc
)
add_library(levyswarm::hw_bridge ALIAS levyswarm_hw_bridge)
target_include_directories(levyswarm_hw_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(levyswarm_hw_bridge PUBLIC levyswarm::sensor_frame)
levyswarm_warnings(levyswarm_hw_bridge)

add_library(levyswarm_bridge_node STATIC node/bridge_config.cc node/bridge_node.cc)
add_library(levyswarm::bridge_node ALIAS levyswarm_bridge_node)
target_include_directories(levyswarm_bridge_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/node)
# config: its ConfigError is what load_bridge_config throws, its checked YAML sections read the file.
target_link_libraries(levyswarm_bridge_node PUBLIC levyswarm::hw_bridge levyswarm::bus levyswarm::config levyswarm::codec
                                            PRIVATE yaml-cpp)
levyswarm_warnings(levyswarm_bridge_node)

add_executable(levyswarm-bridge node/bridge_main.cc)
target_link_libraries(levyswarm-bridge PRIVATE levyswarm::bridge_node levyswarm::process)
levyswarm_warnings(levyswarm-bridge)

# A MAVLink vehicle in a box-shaped tank, for tests and demos without a vehicle.
add_executable(levyswarm-mav-emulator tools/mav_emulator.cc)
target_include_directories(levyswarm-mav-emulator PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(levyswarm-mav-emulator PRIVATE levyswarm::hw_bridge CLI11::CLI11)
levyswarm_warnings(levyswarm-mav-emulator)

# One Thymio driven with a constant command through the driver (calibration, tests).
add_executable(levyswarm-thymio-drive tools/thymio_drive.cc)
target_link_libraries(levyswarm-thymio-drive PRIVATE levyswarm::bridge_node CLI11::CLI11)
levyswarm_warnings(levyswarm-thymio-drive)
