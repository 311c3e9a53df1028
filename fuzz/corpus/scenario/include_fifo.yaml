name: x
vehicle: !include fifo
