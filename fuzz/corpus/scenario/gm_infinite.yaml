name: x
planet: {gm_m3ps2: 1e309}
