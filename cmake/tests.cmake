# tests layer
