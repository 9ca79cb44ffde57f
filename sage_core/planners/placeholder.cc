// Placeholder so that the component library exists before its sources land; remove once it has a .cc.
