# A config that does not match tiny_segmenter.onnx (3 classes for 4 output channels): the loader
# must refuse it naming both files.
model: tiny_segmenter.onnx
input_width: 64
input_height: 48
mean: [0.5, 0.5, 0.5]
std: [0.25, 0.25, 0.25]
channel_classes: [untraversable, rough, optimal]
