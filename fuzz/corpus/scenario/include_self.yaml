name: x
statemachine: !include pathfinder_sequence.yaml
other: !include s.yaml
