commands:
  - straight: {lenght_m: 5}
