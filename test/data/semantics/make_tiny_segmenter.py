#!/usr/bin/env python3
"""Writes tiny_segmenter.onnx: a hand-weighted 1x1 convolution that classifies colours into the
four terrain classes (dark -> untraversable, blue -> undesirable, red -> rough, green -> optimal).
Test data for OnnxSegmenter and the semantic_fusion_node rostest while the trained network
(scripts/train_segmenter) is pending. Needs Debian's python3-onnx (apt-get install python3-onnx).
Deterministic: re-running it gives the same bytes.

Input  'rgb'    float32 [1, 3, 48, 64], (value/255 - 0.5) / 0.25 per channel (R, G, B).
Output 'scores' float32 [1, 4, 48, 64], logits of untraversable, undesirable, rough, optimal.
"""
import os

import numpy as np
import onnx
from onnx import TensorProto, helper, numpy_helper

HERE = os.path.dirname(os.path.abspath(__file__))
W = 4 * np.array([[-1, -1, -1],   # untraversable: dark
                  [-1, -1, 1],    # undesirable: blue
                  [1, -1, -1],    # rough: red
                  [-1, 1, -1]],   # optimal: green
                 dtype=np.float32).reshape(4, 3, 1, 1)
B = 4 * np.array([-2, 0, 0, 0], dtype=np.float32)

conv = helper.make_node("Conv", ["rgb", "W", "B"], ["scores"], kernel_shape=[1, 1])
graph = helper.make_graph(
    [conv], "tiny_segmenter",
    [helper.make_tensor_value_info("rgb", TensorProto.FLOAT, [1, 3, 48, 64])],
    [helper.make_tensor_value_info("scores", TensorProto.FLOAT, [1, 4, 48, 64])],
    initializer=[numpy_helper.from_array(W, "W"), numpy_helper.from_array(B, "B")])
model = helper.make_model(graph, producer_name="marsupial_explorer",
                          opset_imports=[helper.make_opsetid("", 11)])
model.ir_version = 7
onnx.checker.check_model(model)
onnx.save(model, os.path.join(HERE, "tiny_segmenter.onnx"))
print("wrote", os.path.join(HERE, "tiny_segmenter.onnx"))
