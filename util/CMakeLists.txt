# The bottom layer, used by every other: typed errors with their location, name hints, capped
# file reading (and the file source a distributed load replays), atomic output, byte counts, the memory
# this process can still take.
covariant_add_library(covariant_util util
  src/nearest_name.cpp
  src/input_file.cpp
  src/file_source.cpp
  src/format_bytes.cpp
  src/output_file.cpp
  src/available_memory.cpp)
