hosts:
  - {name: base, address: 10.0.0.1, run: local}
  - {name: left, address: 10.0.0.2, run: {netns: erc-left}}
  - {name: right, address: 10.0.0.3, run: {ssh: robot@10.0.0.3}}
world: base
robots: {spread: [left, right]}
