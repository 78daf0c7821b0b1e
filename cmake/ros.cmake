# ros layer
