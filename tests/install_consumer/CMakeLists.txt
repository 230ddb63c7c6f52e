# A separate project that uses an installed gaitcmp through find_package (scripts/test.sh builds it).
cmake_minimum_required(VERSION 3.25)
project(gaitcmp_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(gaitcmp REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE gaitcmp::gaitcmp)
