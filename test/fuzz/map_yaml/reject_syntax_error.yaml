image: m.pgm
  resolution: [
