commands:
  - straight: {length_m: -5}
