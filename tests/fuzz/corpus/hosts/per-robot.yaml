hosts:
  - {name: a, address: 192.168.1.10, run: local}
  - {name: b, address: 192.168.1.11, run: {ssh: pi@192.168.1.11}}
world: a
robots: {0: a, 1: b, 2: b, 3: a, 4: a, 5: b, 6: a, 7: b, 8: a, 9: b, 10: a, 11: b}
