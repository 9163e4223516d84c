# pytest (test/python) as a catkin test target, so that plain `catkin_make run_tests` runs it with the gtests and
# rostests (catkin 0.8 has a helper for nosetests only, which cannot run pytest's fixtures). catkin's run_tests.py
# wrapper records a failure when pytest wrote no result file (crashed, killed). The file is the one
# scripts/setup/run_tests.sh (make test) writes: that script runs the gtest and rostest targets through catkin and
# then pytest itself, with a time limit and stack dumps of its own, so that pytest runs, and counts, once.
catkin_run_tests_target(pytest python pytest.xml
  COMMAND "${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/test/python --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest.xml"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  DEPENDENCIES gesture_learning_nodelets ${${PROJECT_NAME}_EXPORTED_TARGETS})
