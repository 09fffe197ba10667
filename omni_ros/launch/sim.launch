<?xml version="1.0"?>
<!-- The robot in the Bullet simulator, paced to real time:
       roslaunch omni_robot sim.launch [rviz:=false] [use_sim_time:=true] [noise:=ideal]
     omni_driver (~backend sim), robot_state_publisher, diagnostic_aggregator, rviz with
     config/omni.rviz. With use_sim_time:=true the driver publishes /clock from the simulation.
     Every argument of driver.launch is passed through (robot_name:=, laser:=, record:=,
     max_vx_m_s:=, x:= y:= yaw:=, ...; see there). -->
<launch>
  <arg name="rviz" default="true"/>
  <arg name="use_sim_time" default="false"/>
  <arg name="rviz_config" default="$(find omni_robot)/config/omni.rviz"/>
  <arg name="robot_name" default=""/>
  <arg name="ns" value="$(eval robot_name if robot_name else '/')"/>
  <arg name="prefix" value="$(eval robot_name + '/' if robot_name else '')"/>

  <param name="/use_sim_time" value="$(arg use_sim_time)"/>

  <include file="$(dirname)/driver.launch" pass_all_args="true">
    <arg name="backend" value="sim"/>
  </include>

  <!-- rviz in the robot's namespace: its relative topics are the robot's; fixed frame NAME/odom -->
  <node if="$(arg rviz)" ns="$(arg ns)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(arg rviz_config) -f $(arg prefix)odom"/>
</launch>
