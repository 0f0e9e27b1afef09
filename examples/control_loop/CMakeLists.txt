# A downstream project that flies hoverguard's flight code in its own loop, with its own vehicle
# model: only hoverguard::control (Eigen) is linked.
cmake_minimum_required(VERSION 3.20)
project(hoverguard_control_loop_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(hoverguard 0.2 REQUIRED COMPONENTS control)
add_executable(control_loop main.cc)
target_link_libraries(control_loop PRIVATE hoverguard::control)
enable_testing()
add_test(NAME control_loop_stops_before_the_wall COMMAND control_loop)
