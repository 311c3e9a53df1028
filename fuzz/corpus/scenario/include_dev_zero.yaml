name: x
vehicle: !include /dev/zero
