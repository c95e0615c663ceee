# One visual sample of a D->T approach (Suh & Kim 2000, §3): everything the learning rule of
# Eq. (11) needs, field for field learning::TrajectorySample, so that a bag of these messages
# holds exactly the D->T feature trajectories and can be replayed to the same weights.
# Published by the ServoController nodelet only while it is in D->T.
std_msgs/Header header     # stamp and frame of the image of this sample
uint64 trial               # servo trial: the number of start calls when it was recorded
uint64 trajectory_class    # index, in the trajectory library, of the class nearest delta_f3
uint64 t                   # visual samples since D [samples]; 0 at D
float64 time_since_d       # t times the visual sampling period [s]
float64 f3                 # measured area F3(t) [px^2]; in a learning trial on a plant with more than one sample of command delay, the area predicted one sample before the command starts (docs/paper_notes.md, "Trials that predict the delay")
float64 f3_reference       # desired area F3^R(t) of class trajectory_class [px^2]
float64 delta_f3           # delta F3 measured at D, which identifies the approach [px^2/sample]
float64 commanded_dx3      # approach step deltaX3 = Psi (Eq. 12) commanded for the next sample, along the line to T [m]
