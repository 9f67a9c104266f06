# OnnxSegmenter config of the hand-weighted test network (make_tiny_segmenter.py).
model: tiny_segmenter.onnx          # relative to this file
input_width: 64
input_height: 48
mean: [0.5, 0.5, 0.5]               # on values scaled to [0, 1], network channel order
std: [0.25, 0.25, 0.25]
output: logits
channel_classes: [untraversable, undesirable, rough, optimal]
