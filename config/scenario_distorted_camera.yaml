# The paper's scenario through a lens that is no pinhole (issue 23, "a camera that behaves like a
# real one"): strong barrel distortion, k1 = -0.3 (plumb_bob order, as camera_info's D). The
# synthetic camera renders the square's edges bowed as the lens bows them; the headless rig
# undistorts the detector's edge points and fits the edges straight in the pinhole's pixels
# (Lens, QuadDetector::setLens), and ScaraSim publishes D in camera_info, so the FeatureExtractor
# nodelet does the same. The shipped
# tables (the paper's pinhole camera) serve unchanged. Read by sim::loadScenario; only what differs
# from the paper's scenario is here.
extends: scenario_paper.yaml

camera:
  distortion: [-0.3, 0.0, 0.0, 0.0, 0.0]   # [k1, k2, p1, p2, k3]: at the image's corners a point is imaged 8.5 % nearer the centre
