# A project outside lt3b's tree that uses the installed package (tests/consumer_test.sh builds it
# against a temporary install).
cmake_minimum_required(VERSION 3.25)
project(lt3b_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(lt3b REQUIRED)
add_executable(lt3b_consumer main.cc)
# All of it, so that every dependency the package declares must resolve.
target_link_libraries(lt3b_consumer PRIVATE lt3b::all)
