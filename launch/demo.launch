<?xml version="1.0"?>
<!-- The simulated landing, live: landing_sim_node publishes the default scenario in real time,
     the estimator tracks it, rviz shows particles, runway markers, the pose and the debug image.
       roslaunch beacon_landing demo.launch rviz:=true
     Another scenario needs its own estimator parameters: landing_sim_bag writes them
     (its estimator-params option). -->
<launch>
  <arg name="scenario" default="$(find beacon_landing)/config/scenarios/default.yaml"/>
  <arg name="params" default="$(find beacon_landing)/config/demo_estimator.yaml"/>
  <arg name="seed" default="1"/>
  <arg name="rate_factor" default="1.0"/>   <!-- 0.5: half real time -->
  <arg name="rviz" default="false"/>

  <node pkg="beacon_landing" type="landing_sim_node" name="landing_sim" output="screen" required="true">
    <param name="scenario" value="$(arg scenario)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="rate_factor" value="$(arg rate_factor)"/>
    <!-- closed exposure loop once the estimator publishes a command -->
    <remap from="exposure_command" to="landing_estimator/exposure_command"/>
  </node>

  <include file="$(find beacon_landing)/launch/landing_estimator.launch">
    <arg name="params" value="$(arg params)"/>
  </include>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find beacon_landing)/config/landing.rviz"/>
</launch>
