# The recognition part: its ROS-free core library, its nodelets (appended to GL_NODELET_SOURCES) and its tools.
