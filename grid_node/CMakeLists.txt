hpp_add_placeholder_node(grid_node "#5" "Single-bus power system, PoC meters, operator events; lockstep time master.")
