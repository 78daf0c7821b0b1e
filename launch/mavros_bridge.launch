<?xml version="1.0"?>
<!-- The autopilot bridge: the landing estimator's pose (runway frame) republished for mavros's
     vision_pose plugin on /mavros/vision_pose/pose_cov (geometry_msgs/PoseWithCovarianceStamped,
     ENU local frame "map"), with the static transform map -> runway it uses. Start it beside the
     estimator (landing_estimator.launch or demo.launch) and mavros:
       roslaunch beacon_landing mavros_bridge.launch runway_azimuth_deg:=107
     runway_azimuth_deg: true heading of the landing direction (clockwise from north), the same
     value as the estimator's runway/azimuth_deg; the map frame's yaw of the runway is 90 - that.
     landing_point_in_map: where the landing point lies in the autopilot's local ENU frame
     (default its origin). See README "Autopilot bridge" for PX4 EKF2 and ArduPilot EK3. -->
<launch>
  <arg name="runway_azimuth_deg"/>
  <arg name="landing_point_in_map" default="[0.0, 0.0, 0.0]"/>
  <arg name="estimator" default="landing_estimator"/>        <!-- the estimator's node name -->
  <arg name="vision_pose_topic" default="/mavros/vision_pose/pose_cov"/>
  <arg name="map_frame" default="map"/>
  <arg name="runway_frame" default="runway"/>
  <arg name="publish_tf" default="true"/>

  <node pkg="beacon_landing" type="vision_pose_bridge" name="vision_pose_bridge" output="screen">
    <param name="runway_azimuth_deg" value="$(arg runway_azimuth_deg)"/>
    <rosparam param="landing_point_in_map" subst_value="true">$(arg landing_point_in_map)</rosparam>
    <param name="map_frame" value="$(arg map_frame)"/>
    <param name="runway_frame" value="$(arg runway_frame)"/>
    <param name="publish_tf" value="$(arg publish_tf)"/>
    <remap from="pose" to="$(arg estimator)/pose"/>
    <remap from="vision_pose" to="$(arg vision_pose_topic)"/>
  </node>
</launch>
