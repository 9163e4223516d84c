# Tests of the recognition part (gtest via gl_add_gtest, rostest via add_rostest / add_rostest_gtest).
