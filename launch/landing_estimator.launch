<?xml version="1.0"?>
<!-- The landing estimator, as a nodelet in a manager (default) or as a standalone node.
     Inputs are remappable; the camera_info topic is always the image topic's sibling
     (e.g. image:=/uav/ir/image_raw reads /uav/ir/camera_info), as with image_transport.
     Outputs are private: <ns>/<name>/pose, odom, guidance, particles, detections, status,
     runway_markers, debug_image; <ns>/<name>/set_parameters is dynamic_reconfigure. -->
<launch>
  <arg name="ns" default="/"/>                          <!-- namespace of the whole estimator -->
  <arg name="name" default="landing_estimator"/>        <!-- node / nodelet name -->
  <arg name="params" default="$(find beacon_landing)/config/landing_estimator.yaml"/>
  <arg name="standalone" default="false"/>              <!-- true: landing_estimator_node, no manager -->
  <arg name="manager" default="landing_manager"/>       <!-- nodelet manager to load into -->
  <arg name="start_manager" default="true"/>            <!-- false: $(arg manager) already runs -->
  <arg name="image" default="camera/image_raw"/>
  <arg name="imu" default="imu/data"/>
  <arg name="altimeter" default="altimeter"/>
  <arg name="magnetometer" default="magnetometer"/>
  <arg name="initialpose" default="initialpose"/>
  <arg name="output" default="screen"/>
  <!-- a command the manager (or the standalone node) runs under, as roslaunch's launch-prefix:
       e.g. "valgrind"; the sanitized tests preload the ASan runtime this way -->
  <arg name="launch_prefix" default=""/>

  <group ns="$(arg ns)">
    <rosparam command="load" file="$(arg params)" ns="$(arg name)"/>
    <remap from="camera/image_raw" to="$(arg image)"/>
    <remap from="imu/data" to="$(arg imu)"/>
    <remap from="altimeter" to="$(arg altimeter)"/>
    <remap from="magnetometer" to="$(arg magnetometer)"/>
    <remap from="initialpose" to="$(arg initialpose)"/>

    <node if="$(eval not standalone and start_manager)" pkg="nodelet" type="nodelet"
          name="$(arg manager)" args="manager" output="$(arg output)"
          launch-prefix="$(arg launch_prefix)"/>
    <node unless="$(arg standalone)" pkg="nodelet" type="nodelet" name="$(arg name)"
          args="load beacon_landing/LandingEstimatorNodelet $(arg manager)" output="$(arg output)"/>
    <node if="$(arg standalone)" pkg="beacon_landing" type="landing_estimator_node"
          name="$(arg name)" output="$(arg output)" launch-prefix="$(arg launch_prefix)"/>
  </group>
</launch>
