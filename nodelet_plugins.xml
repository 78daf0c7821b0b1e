<library path="lib/libbeacon_landing_nodelets">
  <class name="beacon_landing/LandingEstimatorNodelet" type="beacon_landing::LandingEstimatorNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      Pose of a fixed-wing UAV relative to the runway from infrared beacons seen by a forward
      camera, fused with IMU, altimeter and magnetometer by a particle filter.
    </description>
  </class>
</library>
