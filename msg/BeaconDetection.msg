# One bright spot found by the beacon detector.
# Sub-pixel centroid in raw (distorted) image pixels, origin at the top-left pixel's centre.
float32 u
float32 v
# Peak intensity, scaled to [0, 1] of the encoding's full range.
float32 peak
# Peak height above the local mean, in local standard deviations.
float32 contrast
