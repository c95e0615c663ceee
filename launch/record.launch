<launch>
  <!-- Records a run for retraining (docs/record_retrain.md): the ServoController's D->T feature
       trajectories (trajectory_samples), its state and commands, the latched trajectory library
       (reference_trajectories), the features and estimates it ran on, the simulator's ground
       truth and rig_description (robot, square, camera: what retrain checks against the tables)
       when the simulator runs, and TF. Works beside demo.launch, or beside the nodelets on
       a real robot; the bag alone holds everything `retrain` needs. Stop it with Ctrl-C (the bag
       is then closed and indexed); a killed recorder leaves BAG.active, which
       `rosbag reindex BAG.active` repairs.
         roslaunch fuzzy_visual_servo record.launch bag:=/tmp/run.bag [use_sim_time:=true]
       Topics are relative: set ns (or include it in a group) to record a namespaced pipeline. -->
  <arg name="bag" doc="output bag path; absolute, or relative to ROS_HOME (~/.ros)"/>
  <arg name="extra_topics" default="" doc="more topics to record, space separated (e.g. camera/image_raw camera/camera_info)"/>
  <arg name="ground_truth" default="true" doc="also record ground_truth/camera_pose and ground_truth/object_pose (published by ScaraSim only)"/>
  <arg name="record_args" default="" doc="more rosbag record options, e.g. --duration=60 or --lz4"/>
  <arg name="use_sim_time" default="" doc="true or false sets /use_sim_time (true when recording the simulator with the recorder started first); empty leaves it as it is"/>
  <arg name="topics" value="trajectory_samples servo_state features estimate camera_motion reference_trajectories rig_description /tf /tf_static"/>
  <arg name="truth_topics" value="$(eval 'ground_truth/camera_pose ground_truth/object_pose' if str(arg('ground_truth')).lower() == 'true' else '')"/>
  <arg name="ns" default="" doc="namespace to start everything of this file in, relative to the one it is started or included in (empty: that one), e.g. ns:=robot1"/>

  <!-- With ns: this file again inside that namespace, ns cleared (roslaunch refuses an empty one). -->
  <group if="$(eval arg('ns') != '')" ns="$(eval arg('ns') or 'unused')">
    <include file="$(dirname)/record.launch" pass_all_args="true"><arg name="ns" value=""/></include>
  </group>
  <group unless="$(eval arg('ns') != '')">
    <include if="$(eval str(arg('use_sim_time')) != '')" file="$(dirname)/use_sim_time.launch">
      <arg name="value" value="$(arg use_sim_time)"/>
    </include>
    <node pkg="rosbag" type="record" name="record_run" output="screen"
          args="-O $(arg bag) $(arg record_args) $(arg topics) $(arg truth_topics) $(arg extra_topics)"/>
  </group>
</launch>
