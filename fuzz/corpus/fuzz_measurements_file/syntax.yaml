points: [ {leg: "+x run", dx_mm: 0.5
