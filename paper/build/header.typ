// tables: smaller type, tighter cells, ragged-right cells, no typst "Table 1:" numbering
#set figure(numbering: none)
#show figure.where(kind: table): set text(size: 8pt)
#show figure.where(kind: table): set par(justify: false)
#set table(inset: (x: 3pt, y: 3pt))
#show table.cell.where(y: 0): set text(weight: "bold")
