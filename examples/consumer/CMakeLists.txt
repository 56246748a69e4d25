# A program of a lab's own that links dexmpc's installed planner:
#   cmake -S examples/consumer -B build/consumer -DCMAKE_PREFIX_PATH=P && cmake --build build/consumer
cmake_minimum_required(VERSION 3.25)
project(dexmpc_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(dexmpc 0.9 REQUIRED)
add_executable(first_controls first_controls.cc)
target_link_libraries(first_controls PRIVATE dexmpc::planners)
# the installed lift task, the program's default
target_compile_definitions(first_controls PRIVATE DEXMPC_LIFT_TASK="${dexmpc_DATA_DIR}/models/phantom_lift/task.xml")
