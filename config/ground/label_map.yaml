# LabelImageSegmenter: ids of the label image → terrain class. This default reads label images
# that already use the TerrainClass encoding (the simulator's ground truth: 0 untraversable,
# 1 undesirable, 2 rough, 3 optimal); any other id has no class. For a network of your own, list
# its ids per class, e.g. `undesirable: [6, 31, 33]`.
untraversable: [0]
undesirable: [1]
rough: [2]
optimal: [3]
