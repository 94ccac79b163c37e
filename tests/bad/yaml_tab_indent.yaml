# YAML syntax: a tab used for indentation (YAML forbids tabs there).
sagnac: 1
gyro: BAD-TAB
datasheet:
	range: 150 deg/s
	scale_factor: 7 mV/(deg/s)
