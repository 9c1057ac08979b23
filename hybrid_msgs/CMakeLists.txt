cmake_minimum_required(VERSION 3.8)
project(hybrid_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)
find_package(builtin_interfaces REQUIRED)

file(GLOB msg_files CONFIGURE_DEPENDS RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}" "${CMAKE_CURRENT_SOURCE_DIR}/msg/*.msg")
file(GLOB srv_files CONFIGURE_DEPENDS RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}" "${CMAKE_CURRENT_SOURCE_DIR}/srv/*.srv")
list(SORT msg_files)

rosidl_generate_interfaces(${PROJECT_NAME}
  ${msg_files}
  ${srv_files}
  DEPENDENCIES std_msgs builtin_interfaces
)

# Environment hook: `source install/setup.bash` puts the project's venv first on PATH (when the
# workspace was built from a checkout with .venv) and keeps DDS on loopback.
get_filename_component(_hs_msgs_dir "${CMAKE_CURRENT_SOURCE_DIR}" REALPATH)
get_filename_component(HYBRID_SITL_ROOT "${_hs_msgs_dir}" DIRECTORY)
ament_environment_hooks("${CMAKE_CURRENT_SOURCE_DIR}/env-hooks/hybrid_sitl.sh.in")

ament_export_dependencies(rosidl_default_runtime)
ament_package()
