# Label ids of a test label image → terrain classes (LabelImageSegmenter).
untraversable: [1, 2, 300]
undesirable: [6, 31, 33]
rough: [10, 11]
optimal: [20]
