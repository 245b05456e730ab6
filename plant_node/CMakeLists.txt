hpp_add_placeholder_node(plant_node "#5" "Plant controller (WPP, SPP or ESS) with FROB and dispatch.")
