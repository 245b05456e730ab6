hpp_add_placeholder_node(hppc_node "#5" "HPP controller with FROB, reserve dispatch and FRR.")
