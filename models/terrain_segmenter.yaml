# OnnxSegmenter description of terrain_segmenter.onnx (scripts/train_segmenter).
model: terrain_segmenter.onnx
input_width: 160
input_height: 120
mean: [0.40, 0.38, 0.36]
std: [0.22, 0.22, 0.22]
output: logits
channel_classes: [untraversable, undesirable, rough, optimal]
