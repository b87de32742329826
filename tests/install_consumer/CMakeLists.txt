# A user's project against an installed sherd (tests/install_test.cmake).
cmake_minimum_required(VERSION 3.22)
project(install_consumer LANGUAGES CXX)
find_package(sherd 0.1 REQUIRED)
add_executable(install_consumer main.cpp)
target_link_libraries(install_consumer PRIVATE sherd::sherd sherd::eval)
