# FeatureExtractor nodelet (fuzzy_visual_servo/FeatureExtractor): private parameters.
# All of them are also dynamic_reconfigure parameters (cfg/FeatureExtractor.cfg).

# How the square is separated from the background: 0 = Otsu per image, 1 = fixed threshold_value.
threshold_mode: 0
# Grey level used when threshold_mode is 1 [grey level, 0..255].
threshold_value: 128
# Smallest accepted blob area [px^2]; smaller bright regions are ignored.
min_area: 100.0
# Half size of the cv::cornerSubPix search window [px]; shrunk automatically for small squares.
subpixel_window: 4
# A second bright region with at least this fraction of the largest one's area makes the image
# ambiguous (valid: false) [1].
ambiguity_ratio: 0.5
# The blob search runs first on an image this many times smaller, then at full size around the
# winner [1]; 1 searches the full image.
decimation: 4
# Search each image first near where the square was in the previous one (a window 25 % of its
# size larger on each side, the previous image's threshold); the whole image only when that
# fails, after a reset, or with false [bool].
track_roi: true
