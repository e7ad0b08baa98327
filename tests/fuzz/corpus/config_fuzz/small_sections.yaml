logging:
  level: debug
pipeline:
  consume: oldest
tracker: {}
identifier:
  robot_ids: [1, 2, 3]
