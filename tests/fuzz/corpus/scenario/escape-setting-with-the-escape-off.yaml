robots: {count: 3}
controller: {name: erc, stall_window_s: 0.9}
