rosbag2_bagfile_information:
  version: 8
  storage_identifier: mcap
  duration:
    nanoseconds: 60102000000
  starting_time:
    nanoseconds_since_epoch: 1766361600000000000
  message_count: 723
  topics_with_message_count:
    - topic_metadata:
        name: /robot/joint_states
        type: sensor_msgs/msg/JointState
        serialization_format: cdr
        offered_qos_profiles: ""
        type_description_hash: ""
      message_count: 662
    - topic_metadata:
        name: /tracker/status
        type: std_msgs/msg/String
        serialization_format: cdr
        offered_qos_profiles: ""
        type_description_hash: ""
      message_count: 61
  compression_format: ""
  compression_mode: ""
  relative_file_paths:
    - bag_0.mcap
  files:
    - path: bag_0.mcap
      starting_time:
        nanoseconds_since_epoch: 1766361600000000000
      duration:
        nanoseconds: 60102000000
      message_count: 723
  custom_data: ~
  ros_distro: jazzy
