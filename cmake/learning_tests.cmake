# Tests of the learning part: the learner node under rostest (Python unittest); the core is tested by pytest.
add_rostest(test/rostest/learner_node.test DEPENDENCIES ${${PROJECT_NAME}_EXPORTED_TARGETS})
