hpp_add_placeholder_node(asset_node "#5" "Asset controller (WT, PV or ES) with its device physics; one process per asset.")
