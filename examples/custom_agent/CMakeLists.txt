# An outside project that uses beyond as a C++ package: it registers an agent of its own with
# beyond's module registry and evaluates it with beyond's evaluator.
#   cmake -S examples/custom_agent -B build-example -DCMAKE_PREFIX_PATH=<beyond's PREFIX>
cmake_minimum_required(VERSION 3.24)
project(beyond_custom_agent LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(beyond 0.1 REQUIRED)
add_executable(custom_agent main.cpp)
target_link_libraries(custom_agent PRIVATE beyond::eval)
