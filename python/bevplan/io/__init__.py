"""Recordings in and out: ROS 2 bags (rosbag2, sqlite3 or MCAP) read and written through
``rosbags``, without a ROS install."""
