<?xml version="1.0"?>
<!-- omni_driver with its parameters (config/driver.yaml) and the robot model.
     Included by sim.launch and hardware.launch; usable on its own. -->
<launch>
  <arg name="backend" default="sim"/>
  <arg name="driver_config" default="$(find omni_robot)/config/driver.yaml"/>
  <arg name="robot_config" default="$(find omni_robot)/config/robot.yaml"/>
  <arg name="control_config" default="$(find omni_robot)/config/control.yaml"/>
  <arg name="robot_state_publisher" default="true"/>

  <param name="robot_description" textfile="$(find omni_robot)/urdf/omni_robot.urdf"/>

  <node pkg="omni_robot" type="omni_driver" name="omni_driver" output="screen" required="true">
    <rosparam command="load" file="$(arg driver_config)"/>
    <param name="backend" value="$(arg backend)"/>
    <param name="robot_config" value="$(arg robot_config)"/>
    <param name="control_config" value="$(arg control_config)"/>
  </node>

  <node if="$(arg robot_state_publisher)" pkg="robot_state_publisher" type="robot_state_publisher"
        name="robot_state_publisher">
    <param name="publish_frequency" value="50.0"/>
  </node>
</launch>
