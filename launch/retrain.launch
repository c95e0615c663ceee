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

  <node pkg="fuzzy_visual_servo" type="retrain" name="retrain" output="screen" required="true"
        args="$(arg bag_options) --table $(arg table) --out $(arg out) $(arg mode_option) $(arg args)"/>
</launch>
