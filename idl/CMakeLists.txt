# The bus's message types: IDL in ROS 2 layout, turned into C++ by fastddsgen -typeros2 at build
# time (type names pkg::msg::dds_::Type_, as ROS 2 expects). Generated code is never committed.
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(LEVYSWARM_IDL
  builtin_interfaces/msg/Time
  std_msgs/msg/Header
  geometry_msgs/msg/Vector3
  geometry_msgs/msg/Twist
  geometry_msgs/msg/TwistStamped
  rosgraph_msgs/msg/Clock
  levyswarm_msgs/msg/NeighbourReading
  levyswarm_msgs/msg/BeaconReading
  levyswarm_msgs/msg/Sensors
  levyswarm_msgs/msg/SensorsBatch
  levyswarm_msgs/msg/CommandBatch
  levyswarm_msgs/msg/Claim
  levyswarm_msgs/msg/ClaimAck
  levyswarm_msgs/msg/BeaconState
  levyswarm_msgs/msg/BeaconStates
  levyswarm_msgs/msg/BodyPose
  levyswarm_msgs/msg/GroundTruth
  levyswarm_msgs/msg/RunStatus
  levyswarm_msgs/msg/RobotState
  levyswarm_msgs/msg/Obstacle
  levyswarm_msgs/msg/Arena
)
# record/ embeds the same IDL texts as the schemas of its recordings.
set(LEVYSWARM_IDL ${LEVYSWARM_IDL} PARENT_SCOPE)

set(gen_root ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(gen_sources)
foreach(idl ${LEVYSWARM_IDL})
  get_filename_component(dir ${idl} DIRECTORY)
  get_filename_component(name ${idl} NAME)
  set(out ${gen_root}/${dir})
  # fastddsgen also writes the types an IDL includes beside it; it runs in a scratch folder of
  # its own (parallel runs would race on those copies) and only this IDL's files are kept. Its
  # preprocessor's temporary files (fixed names such as Header.idl.cc, in /tmp by default) go
  # there too, or two build trees generating at once break each other's types.
  set(scratch ${CMAKE_CURRENT_BINARY_DIR}/scratch/${idl})
  set(files ${name}.cxx ${name}.h ${name}PubSubTypes.cxx ${name}PubSubTypes.h)
  list(TRANSFORM files PREPEND ${out}/ OUTPUT_VARIABLE outputs)
  list(TRANSFORM files PREPEND ${scratch}/ OUTPUT_VARIABLE scratch_files)
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${scratch} ${out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${scratch}/tmp
    COMMAND ${FASTDDSGEN} -typeros2 -cs -replace -I ${CMAKE_CURRENT_SOURCE_DIR}
            -d ${scratch} -t ${scratch}/tmp ${CMAKE_CURRENT_SOURCE_DIR}/${idl}.idl > /dev/null
    COMMAND ${CMAKE_COMMAND} -E copy ${scratch_files} ${out}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${idl}.idl
    COMMENT "fastddsgen ${idl}.idl"
    VERBATIM)
  list(APPEND gen_sources ${out}/${name}.cxx ${out}/${name}PubSubTypes.cxx)
endforeach()

add_library(levyswarm_msgs STATIC ${gen_sources})
add_library(levyswarm::msgs ALIAS levyswarm_msgs)
target_include_directories(levyswarm_msgs SYSTEM PUBLIC ${gen_root})
target_link_libraries(levyswarm_msgs PUBLIC fastrtps fastcdr)

# The one codec between the robot's frame and command and their messages (above the messages and
# the brain's plain structs; no DDS entity in it).
add_library(levyswarm_codec STATIC codec/src/codec.cc)
add_library(levyswarm::codec ALIAS levyswarm_codec)
target_include_directories(levyswarm_codec PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/codec/include)
target_link_libraries(levyswarm_codec PUBLIC levyswarm::msgs levyswarm::sensor_frame)
levyswarm_warnings(levyswarm_codec)
