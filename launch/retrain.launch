<launch>
  <!-- Wraps the retrain tool (docs/record_retrain.md): retrains an FMFNN table from bags recorded
       with record.launch and writes a new table, never over an input. Use absolute paths: a node
       started by roslaunch runs in ROS_HOME (~/.ros).
         roslaunch fuzzy_visual_servo retrain.launch bag:=/tmp/run.bag out:=/tmp/fmfnn_new.yaml
       then point the ServoController's fmfnn_file at the new table and call its ~reload_tables. -->
  <arg name="bag" doc="bag(s) to retrain from, space separated"/>
  <arg name="out" doc="the new table file; must not be one of the inputs"/>
  <arg name="table" default="$(find fuzzy_visual_servo)/config/rules/fmfnn.yaml" doc="the current FMFNN table to start from"/>
  <arg name="mode" default="" doc="open-loop or closed-loop; empty: open-loop when the bags hold trajectory_samples"/>
  <arg name="args" default="" doc="more options of the tool, e.g. --trials 10 --seed 1 or --eta 1e-6"/>
  <arg name="bag_options" value="$(eval ' '.join('--bag ' + b for b in str(arg('bag')).split()))"/>
  <arg name="mode_option" value="$(eval '--mode ' + arg('mode') if arg('mode') else '')"/>
  <arg name="ns" default="" doc="namespace to start everything of this file in, relative to the one it is started or included in (empty: that one), e.g. ns:=robot1"/>

  <!-- With ns: this file again inside that namespace, ns cleared (roslaunch refuses an empty one). -->
  <group if="$(eval arg('ns') != '')" ns="$(eval arg('ns') or 'unused')">
    <include file="$(dirname)/retrain.launch" pass_all_args="true"><arg name="ns" value=""/></include>
  </group>
  <group unless="$(eval arg('ns') != '')">
    <node pkg="fuzzy_visual_servo" type="retrain" name="retrain" output="screen" required="true"
          args="$(arg bag_options) --table $(arg table) --out $(arg out) $(arg mode_option) $(arg args)"/>
  </group>
</launch>
