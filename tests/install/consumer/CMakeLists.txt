# A program outside the MotionWave tree that uses the installed package: find_package with the motion and laban
# components only. Built by tests/install/install_consumer_test.sh against a scratch install prefix.
cmake_minimum_required(VERSION 3.25)
project(MotionWaveConsumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(MotionWave REQUIRED COMPONENTS motion laban)

add_executable(read_bvh read_bvh.cpp)
target_link_libraries(read_bvh PRIVATE MotionWave::motion MotionWave::laban)
