<?xml version="1.0"?>
<!-- The robot in the Bullet simulator, paced to real time:
       roslaunch omni_robot sim.launch [rviz:=false] [use_sim_time:=true] [noise:=ideal]
     omni_driver (~backend sim), robot_state_publisher, rviz with config/omni.rviz.
     With use_sim_time:=true the driver publishes /clock from the simulation. -->
<launch>
  <arg name="rviz" default="true"/>
  <arg name="use_sim_time" default="false"/>
  <arg name="noise" default="realistic"/>
  <arg name="seed" default="1"/>
  <arg name="rviz_config" default="$(find omni_robot)/config/omni.rviz"/>

  <param name="/use_sim_time" value="$(arg use_sim_time)"/>

  <include file="$(dirname)/driver.launch">
    <arg name="backend" value="sim"/>
  </include>
  <param name="omni_driver/sim/noise" value="$(arg noise)"/>
  <param name="omni_driver/sim/seed" value="$(arg seed)"/>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(arg rviz_config)"/>
</launch>
