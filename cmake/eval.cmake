# eval layer
