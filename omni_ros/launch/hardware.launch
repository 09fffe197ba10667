<?xml version="1.0"?>
<!-- The real robot over the serial link to its master microcontroller:
       roslaunch omni_robot hardware.launch port:=/dev/ttyUSB0 [baud:=115200] [rviz:=true]
     omni_driver (~backend serial), robot_state_publisher, diagnostic_aggregator.
     Every argument of driver.launch is passed through (robot_name:=, laser:=, record:=, ...). -->
<launch>
  <arg name="port" default="/dev/ttyUSB0"/>
  <arg name="baud" default="115200"/>
  <arg name="rviz" default="false"/>
  <arg name="robot_name" default=""/>
  <arg name="ns" value="$(eval robot_name if robot_name else '/')"/>
  <arg name="prefix" value="$(eval robot_name + '/' if robot_name else '')"/>

  <param name="/use_sim_time" value="false"/>

  <include file="$(dirname)/driver.launch" pass_all_args="true">
    <arg name="backend" value="serial"/>
  </include>
  <param name="$(arg prefix)omni_driver/serial/port" value="$(arg port)"/>
  <param name="$(arg prefix)omni_driver/serial/baud" value="$(arg baud)"/>

  <node if="$(arg rviz)" ns="$(arg ns)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find omni_robot)/config/omni.rviz -f $(arg prefix)odom"/>
</launch>
