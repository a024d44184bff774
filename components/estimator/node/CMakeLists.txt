# antiswing-estimator (filled in below)
