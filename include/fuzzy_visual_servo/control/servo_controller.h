#ifndef FUZZY_VISUAL_SERVO_CONTROL_SERVO_CONTROLLER_H
#define FUZZY_VISUAL_SERVO_CONTROL_SERVO_CONTROLLER_H

#include <memory>
#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "fuzzy_visual_servo/common/camera_increment.h"
#include "fuzzy_visual_servo/common/plant.h"
#include "fuzzy_visual_servo/control/rest_views.h"
#include "fuzzy_visual_servo/estimation/fuzzy_estimate.h"
#include "fuzzy_visual_servo/features/quad_features.h"
#include "fuzzy_visual_servo/io/rule_table_file.h"
#include "fuzzy_visual_servo/learning/fmfnn.h"

namespace fuzzy_visual_servo
{
namespace control
{
/// The phases of the two-policy servo of paper §1 and §4 (Fig. 1).
enum class ServoPhase
{
  Idle,     ///< not started, or stopped: no motion
  AToD,     ///< F3 < F3^D: along the line of sight at full speed, holding the gaze
  DToT,     ///< F3 >= F3^D: along the straight line to T, step from the FMFNN
  Arrived,  ///< at T within the tolerances: no motion (tracking mode keeps servoing)
  Lost      ///< the features are not valid: no motion until the square is seen again
};

/// "IDLE", "A_TO_D", "D_TO_T", "ARRIVED", "LOST", as in ServoState.msg.
const char* phaseName(ServoPhase phase);

/// The two control laws (config/law_paper.yaml, config/law_predictive.yaml). Both take the D->T
/// step from the learned networks (Eq. 12, 20) and nothing else; they differ in what the
/// controller knows of the robot.
enum class ControlLaw
{
  /// Eq. (14)-(24) as read in docs/paper_notes.md, on the image as it is: no robot model, no cap
  /// on the step but the robot's own limits.
  Paper,
  /// The same law acting on where the camera will be when its command starts: the motion
  /// commanded but not yet executed (one sample of delay, the lag a/(s + a)) is predicted, the
  /// part of it across the line to T is taken back, and in tracking the square's motion is
  /// predicted too. The step along the line is still the networks' alone.
  Predictive,
};

/// "paper" or "predictive", as in files, parameters and options.
std::string toString(ControlLaw law);
/// @throws std::invalid_argument naming the text when it is neither name.
ControlLaw parseControlLaw(const std::string& text);

/// Parameters of the control law, in the units of the paper's §4 and §5.
struct ServoParameters
{
  ControlLaw law = ControlLaw::Predictive;  ///< see ControlLaw
  double approach_step = 0.011;      ///< A->D translation per visual sample, the maximum speed [m]
  double max_translation = 0.011;    ///< largest translation per axis per visual sample (§5) [m]
  double max_rotation = 0.0872664625997165;  ///< g_beta_m, largest rotation per visual sample [rad]
  double f3_at_d = 1.0;              ///< F3^D: the area at which D->T begins [px^2]
  double target_distance = 0.247;    ///< Z_T: T lies this far in front of the square on its normal [m]
  double kp = 0.7;                   ///< gain on the predicted gaze error, Eq. (23), (24); 0 < kp <= 1 [1]
  /// deltaX6 = roll_gain gamma where roll is actuated: gamma is the square's roll seen from the
  /// camera, so turning the camera by gamma about its axis brings it to 0, [0, 1] [1]
  double roll_gain = 0.5;
  double position_tolerance = 3e-4;  ///< arrival: estimated distance to T [m]
  double angle_tolerance = 0.0035;   ///< arrival: relative yaw and gaze angle [rad]
  bool pitch_and_roll_actuated = false;  ///< false on the SCARA: deltaX4 and deltaX6 are computed, not commanded
  /// Keep servoing at T (moving object, Fig. 11) instead of stopping: past D the reference is
  /// put on T each sample (the FMFNN's step vanishes at the set point, so it cannot follow).
  bool track = false;
  /// In tracking, predict the square's motion from successive images and aim where T will be,
  /// which removes the lag the one-sample delay and the robot's lag would leave (Fig. 11).
  /// Predictive law only.
  bool predict_target_motion = false;
  double target_position_gain = 0.25;  ///< alpha of the alpha-beta tracker of T, (0, 1] [1]
  double target_velocity_gain = 0.05;  ///< beta of the alpha-beta tracker of T, (0, 1] [1]
  /// Robot model of the predictive law: the motion already commanded but not yet seen.
  double lag_pole = 6.5;             ///< each axis follows its commands as a/(s + a) (Fig. 6) [1/s]
  double sample_period = 0.16;       ///< visual sampling period [s]
  /// Visual samples from the image a command answers to the start of its execution (§5: one),
  /// [0, kMaxCommandDelaySamples] [samples]. An image that is itself late (observe()'s
  /// image_age) adds its age to it.
  int command_delay_samples = 1;
  /// The samples from an image's exposure to its command's start on the plant the networks were
  /// learnt on (the shipped tables': one, §5). Where the latency is longer, the predictive law
  /// evaluates Psi (Eq. 12, 20) on the area that plant would have shown: the area predicted
  /// that many samples before the command starts (docs/paper_notes.md, "A law that follows the
  /// plant"); [0, kMaxCommandDelaySamples] [samples].
  int network_latency_samples = 1;
  /// The lag pole of the plant the networks were learnt on (the tables' plant:, the shipped
  /// ones' 6.5) [1/s]: with it and network_latency_samples the predictive law runs the networks
  /// on their own plant once, along the L path, for the motion that plant has under way at
  /// each distance to T (the "learnt motion", see credit_learnt_motion).
  double network_lag_pole = 6.5;
  /// The predictive law credits the motion under way along the line to T as the networks'
  /// plant had it under way at that distance, instead of as the model says it is: the networks
  /// learnt their steps with that motion in flight, so a robot with less under way (at rest
  /// after an overshoot, a slower lag) still closes to T instead of resting where the networks'
  /// step vanishes, a few mm before it (docs/paper_notes.md, "The motion the networks learnt
  /// with"). Off only for its ablation; not a ROS parameter.
  bool credit_learnt_motion = true;
  /// The predictive law, at rest in D->T near T (kRestRadius), decides on the mean of the
  /// images taken at rest instead of the last one (RestViews): it arrives where that mean is
  /// within the tolerances by more than its standard error, holds still for another image while
  /// the mean cannot tell noise from an offset, corrects toward the mean, and an arrival holds
  /// only while the mean of the images at rest, plus its standard error, stays within
  /// kArrivalContradiction times the tolerances (docs/paper_notes.md, "Arriving through image
  /// noise"). Off only for its ablation: an image's noise then decides, and with sigma = 6 grey
  /// levels the servo reported ARRIVED 0.53 mm from T; not a ROS parameter.
  bool average_at_rest = true;
  /// With average_at_rest, a correction toward the mean of the images at rest keeps them: once
  /// the model says it has run out, they are moved into the camera's new frame by the motion the
  /// model executed (RestViews::moveFrame) and averaged with the images after it, so that each
  /// correction starts from a better mean than the last instead of from one image again (docs/
  /// paper_notes.md, "Arriving through image noise"). Not where pitch and roll are actuated (the
  /// model's frame change is the SCARA's: a translation and a yaw). Off only for its ablation;
  /// not a ROS parameter.
  bool carry_rest_views = true;
  /// The predictive law's model of the pitch and roll still under way, where they are actuated
  /// (docs/paper_notes.md, Eq. 23). Off only for its ablation: the model then takes them as
  /// executed at once, as it did before the free camera (the pitch rang and ended 0.85-0.93 deg
  /// off); not a ROS parameter.
  bool model_pending_pitch_and_roll = true;
  /// Learning trials on a plant with more than kNetworkCommandDelaySamples of command delay
  /// predict the excess away (learningTrialParameters()). Off only for its ablation: the trials
  /// then run the paper's law on the late plant, which rings about T; not a ROS parameter.
  bool predictive_trials = true;
};

/// The largest age of an image the model looks back over [samples]; an older image is taken
/// as this old.
constexpr std::size_t kMaxImageAgeSamples = 10;
/// The images after an arrival whose mean estimate must stay within the tolerances for the
/// arrival to hold (ServoController leaves ARRIVED for D->T otherwise).
constexpr std::size_t kArrivalWindow = 3;
/// ... within this many times the tolerances: the margin between arriving and leaving, so that
/// the estimate's scatter at rest (about 0.1 mm with the paper's image noise) does not take back
/// an arrival it made (hysteresis).
constexpr double kArrivalContradiction = 1.5;
/// The predictive law begins to collect its images at rest (ServoParameters::average_at_rest)
/// within this many arrival position tolerances of T (3 mm by default: about five times the
/// scatter of one image's estimate of T there with sigma = 6 grey levels of noise, where single
/// images were seen up to 2.1 mm off), and goes on while the camera stays at rest.
constexpr double kRestRadius = 10.0;
/// The images at rest the mean takes at least before the servo arrives on it or corrects
/// toward it (two: one image says nothing of its noise), before it takes back an arrival (so
/// that one image off among few does not), and at most since its last correction (then it
/// corrects toward their mean).
constexpr std::size_t kRestViewsToCorrect = 2;
constexpr std::size_t kRestViewsToContradict = 5;
constexpr std::size_t kRestViewsMax = 32;
/// The images at rest the mean keeps at most, through the corrections toward it
/// (ServoParameters::carry_rest_views): the oldest goes beyond.
constexpr std::size_t kRestViewsCapacity = 256;

/// What the controller knows after a sample, for ServoState and the experiments.
struct ServoStatus
{
  ServoPhase phase = ServoPhase::Idle;
  std::size_t samples_in_phase = 0;  ///< visual samples since the phase began (0 on its first)
  double f3 = 0.0;                   ///< measured area [px^2]
  double f3_equivalent = 0.0;        ///< the area the L path shows at this distance to T [px^2]
  /// The measured area as the range table predicts it at the networks' horizon (f3 where the
  /// horizon is the image): where a late plant's learning trial learns (learningTrialParameters()) [px^2]
  double f3_at_horizon = 0.0;
  /// delta F3 that identifies the approach for Eq. (12) [px^2/sample]: the area change the L path
  /// shows at D for the speed at which the camera closes in on T, measured over the last sample;
  /// frozen at D once in D->T (docs/paper_notes.md, Eq. 12).
  double delta_f3 = 0.0;
  learning::ClassBracket bracket;    ///< the two networks Eq. (12) blends for delta_f3, and the weight
  double approach_step = 0.0;        ///< Psi of Eq. (12) used in D->T [m]
  double pitch_increment = 0.0;      ///< deltaX4 of Eq. (23), computed also where pitch is not actuated [rad]
  bool limited = false;              ///< the robot's per-sample limits changed the command of this sample
  /// The estimate put the camera at T at rest, but the features said they must not be arrived
  /// on (QuadFeatures::reason of valid features, e.g. an over-exposed square): this sample did
  /// not arrive, and the servo stays in D->T (issue 23, "never arrived when it is not").
  bool arrival_refused = false;
  /// Why this sample is LOST (the features' or the estimate's reason, e.g. "stale: no estimate"
  /// when the ROS controller answers features its estimate never came for), or why its arrival
  /// was refused; empty otherwise.
  std::string reason;
  Eigen::Vector3d target_motion = Eigen::Vector3d::Zero();  ///< T's estimated motion per sample, camera frame [m]
  double position_error = 0.0;       ///< estimated distance to T [m]
  double yaw_error = 0.0;            ///< estimated relative yaw beta [rad]
  double gaze_error = 0.0;           ///< gaze angle g_beta [rad]
};

struct ServoCommand
{
  CameraIncrement increment;  ///< to execute from the next visual sample
  ServoStatus status;
};

/// How Eq. (12) identifies an approach (ServoStatus::delta_f3): the area change the L path shows
/// at D, where the square is Z_D = Z(F3^D) away, when the camera closes in on T by `closing` per
/// visual sample: A(Z_D) - A(Z_D + closing), A the range table inverted [px^2/sample].
/// @param range the estimator's F3_hat -> Z table
double deltaF3ForClosing(const io::RuleTable& range, double f3_at_d, double closing);

/// The closing distance per visual sample [m] that deltaF3ForClosing() identifies as delta_f3:
/// the speed at which a servo must reach D to be taken for that trajectory class.
/// @throws std::invalid_argument for a delta_f3 no closing in [0, 0.1 m] gives.
double closingForDeltaF3(const io::RuleTable& range, double f3_at_d, double delta_f3);

/// The parameters of a learning trial of one trajectory class (§3, Fig. 9), from those of the
/// servo: the paper's law (nothing predicted), D->T from the class's F3^D, and A->D at the speed
/// with which the class passes D (closingForDeltaF3() of its key, at most max_translation), so
/// that the trial reaches D the way a servo of that class does. For the class that passes D at
/// full speed this is the paper's "maximum velocity unless F3 < F3^D".
/// On a plant whose command delay exceeds kNetworkCommandDelaySamples the trial's law is the
/// predictive one instead, with the networks' latency set to that (network_latency_samples,
/// network_lag_pole = lag_pole): the step is Psi of the area the camera will show one sample
/// before the command starts, so Psi learns as on the paper's delay (docs/paper_notes.md,
/// "Trials that predict the delay"). Off with servo.predictive_trials = false (its ablation).
ServoParameters learningTrialParameters(ServoParameters servo, const io::RuleTable& range,
                                        const learning::DesiredTrajectory& trajectory);

/// `servo` with the predictive law's model of `model`: its visual period (sample_period), command
/// delay and lag pole (the law models one pole, the translations', for every axis).
ServoParameters withPlantModel(ServoParameters servo, const Plant& model);

/// `servo` for networks learnt on `learnt`: Psi is evaluated on the area that plant would have
/// shown (network_latency_samples = its command delay).
ServoParameters withNetworksLearntOn(ServoParameters servo, const Plant& learnt);

/// The two-phase visual servo of paper §4 (Fig. 1) on the fuzzy estimates:
///
/// A->D: turn toward the square (Eq. 14, at most g_beta_m per sample), then approach it along the
///       line of sight at full speed while holding the gaze.
/// D->T: estimate T in the camera frame from Z_c*, alpha, beta, g_alpha, g_beta (Eq. 17-19), move
///       along the line to it by Psi (Eq. 12, 20) and turn by E_beta + kp g_beta (Eq. 22, 24).
///
/// ControlLaw::Predictive acts on where the camera will be when its command starts: the robot
/// executes a command one visual sample after the image it answers and follows it through the
/// lag a/(s + a), so the controller keeps the part of its earlier commands not yet executed
/// (a world-fixed displacement and heading change) and plans from there: it cancels the part of
/// that motion across the desired line; the step along it is the networks' (docs/paper_notes.md).
///
/// A visual sample is observe() then act(): update() does both. A learning trial of §3
/// (startTrial()) is the one servo whose D->T step is not the networks': act(trial_step) takes
/// the trial's deltaX3, which the caller computes from the status observe() returned (the F3 and
/// the delta F3 identified at D), and moves it along the line of sight toward the square (Eq. 4);
/// a trial never arrives, its caller ends it (stop()).
class ServoController
{
public:
  /// @param networks the learned G_i and their delta_F3 keys (Eq. 12)
  /// @param range_table the estimator's F3_hat -> Z table, inverted to the area the L path shows
  ///        at a given distance
  ServoController(learning::FmfnnSet networks, const io::RuleTable& range_table, const ServoParameters& parameters);

  /// Begins a servo with the robot at rest (the motion model starts empty): A->D, or D->T at once
  /// if the square is already larger than F3^D.
  void start();
  /// Begins a learning trial (§3) with the robot at rest: as start(), but in D->T the step is
  /// the caller's (act(trial_step)) and the trial does not arrive.
  void startTrial();
  /// Stops: Idle, no motion. The motion model keeps running.
  void stop();
  /// A learning trial is under way (startTrial(), not stopped since).
  bool inTrial() const { return trial_; }

  /// One visual sample, the features and the fuzzy estimate of one image: update() is observe()
  /// then act(), and returns the increment to execute from the next sample (zero when Idle,
  /// Arrived or Lost).
  /// @throws std::logic_error in a learning trial's D->T (it needs act(trial_step)).
  ServoCommand update(const features::QuadFeatures& features, const estimation::FuzzyEstimate& estimate);

  /// First half of a sample: the phase, the measured and identified quantities of the image
  /// (ServoStatus but the command's approach_step, pitch_increment and limited).
  /// @param image_age visual samples between the image's exposure and now (0 for an image
  ///        taken this sample; a late image, e.g. `--fault delay=K`, is K): the predictive law
  ///        plans from the motion under way at the exposure, over the age and the command delay
  /// @throws std::logic_error when the last observe() was not followed by act().
  const ServoStatus& observe(const features::QuadFeatures& features, const estimation::FuzzyEstimate& estimate,
                             std::size_t image_age = 0);
  /// After observe(): whether this sample is a learning trial's D->T sample, whose step the
  /// caller gives (act(trial_step)).
  bool needsTrialStep() const;
  /// Second half: the command, D->T with the networks' step.
  /// @throws std::logic_error without observe() before, or when needsTrialStep().
  ServoCommand act();
  /// Second half of a learning trial's D->T sample: deltaX3 [m] toward the square along the line
  /// of sight.
  /// @throws std::logic_error without observe() before or unless needsTrialStep();
  ///         std::invalid_argument for a step that is not finite.
  ServoCommand act(double trial_step);
  /// Drops the image observe() took without a command (no motion for it), e.g. when the trial's
  /// step could not be computed; the next observe() may follow.
  void discardObservation();
  /// `samples` visual samples passed without an image (dropped or occluded upstream) since the
  /// last one: the robot executed no new command in them. The robot model runs them out, and the
  /// next image's closing speed is measured over all of them.
  void skipSamples(std::size_t samples);

  ServoPhase phase() const { return status_.phase; }
  const ServoStatus& status() const { return status_; }
  const ServoParameters& parameters() const { return parameters_; }
  void setParameters(const ServoParameters& parameters);
  const learning::FmfnnSet& networks() const { return networks_; }
  void setNetworks(learning::FmfnnSet networks)
  {
    networks_ = std::move(networks);
    setParameters(parameters_);  // the classes' speeds at D follow the keys
  }

private:
  /// The motion of the commands whose execution has started, not yet executed, in the camera
  /// frame of one visual sample (the predictive law's robot model).
  struct StartedMotion
  {
    Eigen::Vector3d translation = Eigen::Vector3d::Zero();  ///< [m]
    double yaw = 0.0;    ///< about camera y [rad]
    double pitch = 0.0;  ///< about camera x [rad]
    double roll = 0.0;   ///< about camera z [rad]
  };
  /// A command and the visual sample its execution starts at.
  struct IssuedCommand
  {
    std::uint64_t start = 0;
    CameraIncrement increment;
  };
  /// The robot model run from an image's exposure to the start of the new command.
  struct Forecast
  {
    Eigen::Vector3d move = Eigen::Vector3d::Zero();  ///< camera displacement, exposure's frame [m]
    double turn = 0.0;                               ///< camera turn [rad]
    /// The same over the one sample to the next image's exposure, for the tracker of T.
    Eigen::Vector3d move_next = Eigen::Vector3d::Zero();
    double turn_next = 0.0;
    /// Samples from the exposure to the command's start: the image's age plus the command delay.
    std::size_t latency = 0;
    StartedMotion pending;  ///< under way when the command starts, in that frame
    /// The camera displacement and turn from the exposure to network_latency_samples before the
    /// command starts, where Psi is evaluated: forward when the latency is longer than that,
    /// back over the samples before the exposure when it is shorter.
    Eigen::Vector3d move_network = Eigen::Vector3d::Zero();
    double turn_network = 0.0;
  };
  void addStarted(StartedMotion& m, const CameraIncrement& c) const;
  /// exp(-a T): the part of a started motion the lag a/(s + a) leaves unexecuted after a sample.
  double keepPerSample() const;
  /// One visual sample of the lag: returns the translation executed in it (in the frame the
  /// sample starts in) and sets `turn` to the heading change executed; `m` becomes the rest, in
  /// the frame the sample ends in.
  static Eigen::Vector3d runOneSample(StartedMotion& m, double keep, double* turn);
  /// The unexecuted motion under way now, of the started and the issued commands alike.
  StartedMotion unexecutedNow() const;
  /// Nothing for the paper's law, which knows no robot model.
  Forecast forecast(std::size_t image_age) const;
  /// The distance to T [m] at the forecast's network horizon, counted negative past T (as the
  /// area then exceeds F3^T on the L path), for equivalentArea().
  double networkDistance(const Eigen::Vector3d& object, const Eigen::Vector3d& target, const Forecast& f) const;

  /// Everything the law needs, in the camera frame the robot will have when the new command
  /// starts (command_delay_samples after the image, plus its age), with the motion still
  /// pending then. For the paper's law, which knows no robot model, nothing is pending and this
  /// is the image's frame.
  struct Geometry
  {
    Eigen::Vector3d object = Eigen::Vector3d::Zero();      ///< the square's centre [m]
    Eigen::Vector3d target = Eigen::Vector3d::Zero();      ///< T [m]
    Eigen::Vector3d target_now = Eigen::Vector3d::Zero();  ///< T in the frame of the image itself [m]
    /// Whether T lies between the camera and the square (or beside the camera), in the image's
    /// frame: false once the camera has passed T toward the square.
    bool before_target = true;
    Eigen::Vector3d move = Eigen::Vector3d::Zero();     ///< camera displacement until the command starts [m]
    double turn = 0.0;                                  ///< camera turn until the command starts [rad]
    Eigen::Vector3d move_next = Eigen::Vector3d::Zero();  ///< ... until the next image's exposure [m]
    double turn_next = 0.0;                               ///< ... until the next image's exposure [rad]
    std::size_t latency = 0;                              ///< Forecast::latency [samples]
    double network_distance = 0.0;                        ///< networkDistance() [m]
    /// The area at the networks' horizon over the area of the image (the range table at the
    /// square's predicted depth); 1 where the horizon is the image [1].
    double area_growth_at_horizon = 1.0;
    Eigen::Vector3d pending = Eigen::Vector3d::Zero();  ///< translation commanded, not yet executed [m]
    double pending_yaw = 0.0;                           ///< rotation about camera y not yet executed [rad]
    double pending_pitch = 0.0;                         ///< ... about camera x (where actuated) [rad]
    double pending_roll = 0.0;                          ///< ... about camera z (where actuated) [rad]
    double distance_to_target_now = 0.0;                ///< at the image [m]
  };
  /// What observe() left for act().
  enum class Observed
  {
    Nothing,  ///< no observe() since the last act()
    Still,    ///< at rest: no motion
    Lost,     ///< the target is lost: stop (the predictive law cancels the motion still under way)
    Arrived,  ///< arrived with this image: no motion
    Moving,   ///< a command to compute from geometry_
  };
  void begin(bool trial);
  ServoCommand finish(std::optional<double> trial_step);
  CameraIncrement stopIncrement() const;
  void advanceModel();
  Geometry predictedGeometry(const estimation::FuzzyEstimate& e, std::size_t image_age) const;
  double trackingLead(const Geometry& g) const;
  bool predicts() const { return parameters_.law == ControlLaw::Predictive; }
  void identifyApproach(double distance_to_target);
  /// Whether the images since ARRIVED, this one included, contradict it.
  bool contradictsArrival(const estimation::FuzzyEstimate& e);
  /// The predictive model's motion still under way has run out (below half the tolerances).
  bool modelAtRest() const;
  /// Whether the predictive law decides on the images at rest (average_at_rest).
  bool averagesAtRest() const;
  /// ... and keeps them through a correction toward their mean (carry_rest_views).
  bool carriesRestViews() const;
  /// ... and a correction toward their mean that kept them is under way.
  bool keepsRestViewsThroughCorrection() const;
  /// The bound of the images at rest within `scale` times the arrival tolerances.
  bool withinTolerances(const RestViews::Bound& b, double scale) const;
  /// The estimate within `scale` times the arrival tolerances (distance, yaw and gaze; pitch
  /// and roll where actuated).
  bool withinTolerances(const estimation::FuzzyEstimate& e, double distance_to_target, double scale = 1.0) const;
  CameraIncrement approachAlongLineOfSight(const Geometry& g) const;
  /// `under_way`: the motion along `direction` credited as under way (the model's when unset).
  CameraIncrement approachAlongLine(const Geometry& g, const Eigen::Vector3d& direction, double step,
                                    std::optional<double> under_way = std::nullopt) const;
  CameraIncrement trackTarget(const Geometry& g, double step) const;
  double equivalentArea(const estimation::FuzzyEstimate& e, double distance_to_target) const;
  double networkStep(double f3);
  double arrivalStep() const;
  /// A quantity of each class, blended over the two classes Eq. (12) brackets as it blends the networks.
  double blendedOverClasses(const std::function<double(std::size_t)>& of_class) const;
  /// The motion along the line to T the networks' plant had under way at the start of a
  /// command answering an image this far from T [m], blended over the classes as Eq. (12)
  /// blends the networks.
  double learntMotionUnderWay(double distance_to_target) const;
  /// Runs the networks of class `k` on their own plant along the L path (see learnt_motion_).
  void learnMotionUnderWay(std::size_t k);
  double closingAt(double delta_f3) const;
  Eigen::Vector3d towardSquareThroughTarget(const Geometry& g) const;
  void estimateTargetMotion(Geometry& g);
  double gazeRotation(const Geometry& g, const Eigen::Vector3d& translation, double gain) const;
  double pitchRotation(const Geometry& g, const Eigen::Vector3d& translation, double gain) const;
  CameraIncrement limit(CameraIncrement c, bool* limited) const;
  void enter(ServoPhase phase);
  void remember(const CameraIncrement& c);

  learning::FmfnnSet networks_;
  fuzzy::TakagiSugenoTable area_at_distance_;  ///< Z [m] -> F3 [px^2], the range table inverted
  fuzzy::TakagiSugenoTable distance_at_area_;  ///< F3_hat [px^2] -> Z [m], the range table
  ServoParameters parameters_;
  ServoStatus status_;
  ServoPhase resume_phase_ = ServoPhase::AToD;  ///< where Lost returns to
  bool trial_ = false;                          ///< a learning trial (startTrial())
  Observed observed_ = Observed::Nothing;
  Geometry geometry_;                           ///< of the image observed, for act()
  estimation::FuzzyEstimate estimate_;          ///< of the image observed, for act()
  double distance_at_d_ = 0.0;  ///< Z at F3^D on the L path, from the range table [m]
  std::optional<double> previous_distance_;  ///< estimated distance to T at the last image seen [m]
  std::size_t samples_since_previous_ = 1;   ///< visual samples from that image to the next one
  RestViews since_arrival_{ kArrivalWindow };  ///< the last kArrivalWindow images since ARRIVED
  RestViews at_rest_{ kRestViewsCapacity };    ///< the images at rest in D->T (average_at_rest)
  bool from_rest_mean_ = false;  ///< the command of act() corrects toward the mean of at_rest_
  std::size_t rest_views_since_correction_ = 0;  ///< views added to at_rest_ since it last corrected
  /// The model's camera motion since the last view of at_rest_, as the map of a point's
  /// coordinates in that view's frame to the present one.
  Eigen::Isometry3d since_rest_view_ = Eigen::Isometry3d::Identity();
  std::vector<double> class_steps_;  ///< per class, the closing distance per sample it passed D with [m]
  /// Per class, the networks run on their own plant along the L path from D (the predictive
  /// law): the distance to T at each image [m] (decreasing) and the motion along the path then
  /// under way at the start of its command [m].
  struct LearntMotion
  {
    std::vector<double> distance;
    std::vector<double> under_way;
  };
  std::vector<LearntMotion> learnt_motion_;
  std::uint64_t sample_ = 0;  ///< visual samples since begin()
  /// The started motion at each of the last samples, the newest (sample_) last.
  std::deque<StartedMotion> history_ = std::deque<StartedMotion>(1);  ///< never empty
  /// Commands that start after the oldest sample of history_, in the order issued.
  std::deque<IssuedCommand> issued_;
  std::optional<Eigen::Vector3d> expected_target_;  ///< T as the last image predicted it for this one
  Eigen::Vector3d target_motion_ = Eigen::Vector3d::Zero();          ///< filtered, per sample [m]
};

}  // namespace control
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_CONTROL_SERVO_CONTROLLER_H
