# YAML syntax: `arw` is indented less than its sibling.
sagnac: 1
gyro: BAD-INDENT
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
model:
  noise:
      quantization: 0.14 arcsec
    arw: 0.04 deg/sqrt(h)
