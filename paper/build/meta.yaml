margin:
  x: 2cm
  y: 2cm
fontsize: 10pt
papersize: a4
