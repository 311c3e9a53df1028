name: x
vehicle: !include folder
