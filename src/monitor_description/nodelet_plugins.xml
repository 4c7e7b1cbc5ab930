<library path="lib/libmonitor_description_nodelets">
  <class name="monitor_description/ArmJointPublisherNodelet"
         type="monitor_description::ArmJointPublisherNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Publishes /joint_states of the two rotating arms (model angle or encoder).</description>
  </class>
</library>
