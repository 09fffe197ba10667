<?xml version="1.0"?>
<!-- The real robot over the serial link to its master microcontroller:
       roslaunch omni_robot hardware.launch port:=/dev/ttyUSB0 [baud:=115200] [rviz:=true]
     omni_driver (~backend serial) and robot_state_publisher. -->
<launch>
  <arg name="port" default="/dev/ttyUSB0"/>
  <arg name="baud" default="115200"/>
  <arg name="rviz" default="false"/>

  <param name="/use_sim_time" value="false"/>

  <include file="$(dirname)/driver.launch">
    <arg name="backend" value="serial"/>
  </include>
  <param name="omni_driver/serial/port" value="$(arg port)"/>
  <param name="omni_driver/serial/baud" value="$(arg baud)"/>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find omni_robot)/config/omni.rviz"/>
</launch>
