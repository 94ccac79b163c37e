# A spec with comments only.
#
# sagnac: 1
# gyro: VG910Q
