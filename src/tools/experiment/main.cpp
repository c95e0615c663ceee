// experiment: the headless experiments of paper §5 on the same core objects as the nodelets
// (simulator -> feature extractor -> fuzzy estimator -> servo controller), one subcommand per
// source of this folder:
//   train, learning-rules (train.cpp) — desired trajectories from L1..L4 and FMFNN learning
//     (Fig. 9), writes the tables;
//   servo, ablation, track (servo.cpp) — from any start to T with the learnt tables (Fig. 10),
//     and T kept on a moving square (Fig. 11);
//   compare, benchmark, plants (benchmarks.cpp) — beside ViSP's servos, on seeded starts, on a
//     grid of plants.
// Each writes summary.json and CSV time series into its output folder (outputs.h).
#include <iostream>
#include <string>

#include "subcommands.h"

namespace
{
const char* const kUsage =
    "usage: experiment train [--trials N] [--rule printed|paper_sign|membership_weighted] [--eta X]\n"
    "                        [--credit-delay D] [--rules Q] [--hold N] [--date YYYY-MM-DD] [--tables-out DIR]\n"
    "                        [--paper-trials] [COMMON]\n"
    "       experiment learning-rules [--trials N] [--config RULE:ETA:D]... [COMMON]\n"
    "       experiment servo [--start x,y,z[,yaw]]... [--law L] [--network N] [--fault SPEC] [LEARNT] [COMMON]\n"
    "       experiment track [--from x,y,z] [--to x,y,z] [--speed V] [--object-yaw RAD] [--camera x,y,z]\n"
    "                        [--law L] [--network N] [LEARNT] [COMMON]\n"
    "       experiment ablation [--start x,y,z[,yaw]]... [--networks N,N,...] [LEARNT] [COMMON]\n"
    "       experiment compare [--start x,y,z[,yaw]]... [--controllers LIST] [--ibvs-gain L] [--pbvs-gain L]\n"
    "                          [--adaptive-gain L0,LINF,SLOPE] [--max-samples N] [LEARNT] [COMMON]\n"
    "       experiment benchmark [--starts N] [--seed S] [--controllers LIST] [--fault SPEC] [--network N]\n"
    "                            [--ibvs-gain L] [--pbvs-gain L] [--adaptive-gain L0,LINF,SLOPE] [--max-samples N]\n"
    "                            [--track] [LEARNT] [COMMON]\n"
    "       experiment plants [--periods LIST] [--delays LIST] [--lags LIST] [--starts N] [--seed S]\n"
    "                         [--controllers LIST] [--trials N] [--max-samples N] [--laws-dir DIR] [--paper-trials]\n"
    "                         [COMMON]\n"
    "COMMON: [--out DIR] [--scenario FILE] [--urdf FILE] [--rules-dir DIR] [--bag OUT.bag [--force]] [--full-frame]\n"
    "LEARNT: [--fmfnn FILE] [--trajectories FILE] [--laws-dir DIR] [--plant-model tables|scenario]\n"
    "train first identifies the plant's command delay and lag pole from identification moves (seeded commands\n"
    "  along the line of sight against the estimated distances), which trajectories.yaml's plant: and\n"
    "  summary.json's plant record, and derives Eq. (11)'s credit delay and eta from it (--credit-delay, --eta\n"
    "  override). It records the linear moves L1..L4 -> T (one D: where L1 starts to decelerate, or the first\n"
    "  image past it that every move reaches in motion), trains one FMFNN per class for N trials (default 10,\n"
    "  at most 1000; Eq. 11 on the firing rules), each followed by a run with learning frozen, and writes\n"
    "  fmfnn.yaml and trajectories.yaml into --tables-out (default the output folder). On a plant with more\n"
    "  than one sample of command delay the trials predict the rest away, so that the networks learn as on the\n"
    "  paper's delay (docs/paper_notes.md, \"Trials that predict the delay\"); --paper-trials runs the paper's\n"
    "  law there instead (its ablation: the trials ring about T and do not converge).\n"
    "  Deterministic: the same options give byte-identical tables.\n"
    "learning-rules trains with each --config (default: Eq. 11 as printed and the variants of docs/experiments.md)\n"
    "  side by side and writes one table; no tables are written.\n"
    "servo servos from each --start (default A1..A4 of the scenario) to T; positions in metres in the robot\n"
    "  frame, yaw in radians (default 0: looking along robot +X). Exits 1 unless every start arrived, and\n"
    "  when an ARRIVED is contradicted by the ground truth (more than 0.5 mm from T: a false arrival).\n"
    "  --fault SPEC: camera faults, comma-separated: drop=P (chance an image is lost), delay=K (images arrive K\n"
    "  samples late), jitter=MS (each image a further random 0..MS ms late), repeat=P (the previous frame again\n"
    "  instead of the new one), occlude=N[@S|@D+S] (the square hidden for N samples, N = forever for good, from\n"
    "  sample S or S samples after D), noise=SIGMA [grey], blur=SIGMA [px], seed=N; e.g. --fault drop=0.1 or\n"
    "  --fault occlude=3@D+2 (docs/file_formats.md, Faults).\n"
    "track moves the square from --from to --to at --speed [m/s] with the camera starting at rest at --camera,\n"
    "  looking at it (default the scenario's tracking block, Fig. 11).\n"
    "ablation servos from each start with both laws and each of --networks (default learned,initial,constant:11).\n"
    "compare servos from each start with each of --controllers (default fuzzy-predictive,fuzzy-paper,ibvs,\n"
    "  ibvs-adaptive,pbvs; also ibvs-desired, pbvs-cdmc, ibvs-true-depth, ibvs-adaptive-true-depth), ViSP's vpServo\n"
    "  for the classic ones, masked to the SCARA's axes; --ibvs-gain, --pbvs-gain L [1/s] their constant gains\n"
    "  (default 1 and 0.75), --adaptive-gain vpAdaptiveGain's lambda(0), lambda(inf) [1/s] and slope (default\n"
    "  2,0.5,30); --max-samples N per run (default 300); writes summary.json, compare.md and one CSV per run\n"
    "  (compare_<start>_<controller>.csv). Exits 1 unless every run arrived within 0.5 mm.\n"
    "benchmark runs every --controllers (default all five of compare's) from the same --starts N seeded random\n"
    "  starts (default 100, at most 100000; --seed S, default 1), each coordinate uniform in the scenario's\n"
    "  benchmark: block; a draw out of reach or without the square wholly in view is drawn again and counted.\n"
    "  Success: the controller's arrival rule (ARRIVED for the fuzzy laws) with the ground truth within 0.5 mm\n"
    "  of T (and 0.3 deg on the free camera); an arrival the ground truth contradicts is a false arrival.\n"
    "  Writes summary.json (per controller: success rate with its 95 % Wilson interval, samples median / p90 /\n"
    "  max, final error, overshoot, and the same by thirds of distance to T), benchmark.md (printed too) and\n"
    "  runs.csv (one line per run); progress on stderr. The same seed gives the same files byte for byte.\n"
    "  --track: instead, --starts N (default 50) seeded motions of the square from the scenario's tracking\n"
    "  start, each in a direction uniform on the sphere at 1-5 mm/s for 12 s, the camera starting at rest at\n"
    "  T; per controller (default fuzzy-predictive,fuzzy-paper,ibvs) the steady error's median and p90 along\n"
    "  the camera's Y axis and in 3-D, over the second half of each motion.\n"
    "plants trains and benchmarks every plant of a grid: visual period --periods (default 0.04,0.08,0.16 s) x\n"
    "  command delay --delays (default 0,1,2,3 samples) x lag pole --lags (default 3,6.5,15 1/s, translations\n"
    "  and rotations), each the --scenario with its per-sample limits scaled so that the speeds per second stay.\n"
    "  Each plant: <name>.yaml (the scenario), <name>/train (train with its defaults, --trials N) and\n"
    "  <name>/benchmark (--starts N seeded starts, default 30, of --controllers, default\n"
    "  fuzzy-predictive,fuzzy-paper,ibvs). Writes plants.md (one row per plant, printed too) and summary.json;\n"
    "  a plant whose training fails is a row saying why. Progress on stderr. A benchmark, not a test: the\n"
    "  default grid takes about fifty times one train of the paper's plant.\n"
    "--law paper|predictive: the control law, law_<L>.yaml in --laws-dir (default the package's config/;\n"
    "  default law predictive).\n"
    "--plant-model tables|scenario: the predictive law's model of the robot (visual period, command delay, lag\n"
    "  pole): the plant the trajectory library records (default; the paper's for a library that records none),\n"
    "  or the scenario's, i.e. the law told the simulated plant. A scenario whose plant is not the tables' is\n"
    "  named once on stderr with the fields that differ.\n"
    "--network learned|initial|constant:MM: the learnt tables, Eq. (3)'s rules before learning, or every weight\n"
    "  commanding MM millimetres.\n"
    "Output: --out DIR (default a new runs/<subcommand>-<n>) gets summary.json and CSV time series\n"
    "  (train also initial_fmfnn.yaml, the networks before learning; ablation and learning-rules a Markdown\n"
    "  table); --bag OUT.bag also writes the runs with the topics record.launch records (features, estimate,\n"
    "  camera_motion, servo_state, trajectory_samples, ground_truth/*, reference_trajectories); an existing\n"
    "  OUT.bag is replaced only with --force. Nothing is written over an input or anything but a regular file,\n"
    "  and a subcommand that fails writes nothing: the outputs are written once everything ran.\n"
    "--full-frame: search every image whole for the square (default: track its region from image to image,\n"
    "  the whole image only when the track is lost; features::FeatureTracker).\n"
    "Tables: --rules-dir DIR holds the estimator's yaw.yaml, pitch.yaml, range.yaml (default the package's\n"
    "  config/rules); --fmfnn and --trajectories default to config/rules/fmfnn.yaml, trajectories.yaml.\n";
}  // namespace

int main(int argc, char** argv)
{
  using namespace experiment_tool;
  return fvs::tools::runTool("experiment", kUsage, [&] {
    if (argc >= 2 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h"))
    {
      std::cout << kUsage;
      return 0;
    }
    if (argc < 2)
      throw fvs::tools::UsageError("missing subcommand (train, learning-rules, servo, track, ablation, compare, benchmark or plants)");
    const std::string command = argv[1];
    const std::set<std::string>& learnt = kLearnt;
    const auto options = [&](const std::set<std::string>& valued, const std::set<std::string>& flags = kFlags) {
      fvs::tools::Options o(argc - 1, argv + 1, valued, flags);
      if (!o.positional().empty())
        throw fvs::tools::UsageError("unexpected argument " + o.positional().front());
      return o;
    };
    if (command == "train")
      return train(options(with(kCommon, kTrain), kTrainFlags));
    if (command == "learning-rules")
      return learningRules(options(with(kCommon, { "--trials", "--config" })));
    if (command == "servo")
      return servo(options(with(with(with(kCommon, learnt), kLaw), { "--start", "--law", "--network", "--fault" })));
    if (command == "ablation")
      return ablation(options(with(with(with(kCommon, learnt), kLaw), { "--start", "--networks" })));
    if (command == "compare")
      return compare(options(with(with(with(kCommon, learnt), kLaw),
                                   { "--start", "--controllers", "--ibvs-gain", "--pbvs-gain", "--adaptive-gain", "--max-samples" })));
    if (command == "benchmark")
      return benchmark(options(with(with(with(kCommon, learnt), kLaw), kBenchmark), with(kFlags, { "--track" })));
    if (command == "plants")
      return plants(options(with(kCommon, { "--periods", "--delays", "--lags", "--starts", "--seed", "--controllers",
                                            "--max-samples", "--trials", "--laws-dir" }),
                            kTrainFlags));
    if (command == "track")
      return track(options(with(with(with(kCommon, learnt), kLaw),
                                 { "--from", "--to", "--speed", "--object-yaw", "--camera", "--law", "--network" })));
    throw fvs::tools::UsageError("unknown subcommand '" + command +
                                 "' (train, learning-rules, servo, track, ablation, compare, benchmark or plants)");
  });
}
