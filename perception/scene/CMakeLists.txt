# hestia::perception scene: hazards, doors and objects from point clouds (issue #7).
